"""The ``robustlv`` command line: one module per subcommand, wired in :mod:`robustlv.cli.main`.

The commands run BLAS and LAPACK on one thread per process unless the user's environment says otherwise:
robustlv's matrices are small (a closed loop of 40 to 200 states), where a multi-threaded OpenBLAS spends more
on its threads than it saves, and parallel work is spread over slices and samples (the Dask workers, which
Dask also starts with one BLAS thread). Measured on a 2-core machine with other work running, the analysis
of T420 with five uncertain parameters took 3.6 times the CPU with OpenBLAS's default threads (40 s against
11 s). Set before numpy is first imported.
"""

import os

for _variable in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")
