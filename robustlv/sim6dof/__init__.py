"""The non-linear 6-DOF flight from lift-off to orbit insertion (reference document section 6).

``flight_vehicle(case)`` assembles the vehicle of a case, ``fly(vehicle)`` flies it and returns a
:class:`~robustlv.sim6dof.flight.Flight` whose ``history`` is a
:class:`robustlv.sim.history.TimeHistory` (arrays with named columns).
"""

from robustlv.sim6dof.flight import Flight, fly
from robustlv.sim6dof.vehicle import FlightVehicle, flight_vehicle, nominal_parameters

__all__ = ["Flight", "FlightVehicle", "flight_vehicle", "fly", "nominal_parameters"]
