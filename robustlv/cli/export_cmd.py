"""``robustlv export CASE SLICE --what model|loop|lft|mu --format mat|json --out FILE``: a slice for MATLAB.

A ``.mat`` file holds top-level ``A, B, C, D`` and ``StateName``,
``InputName``, ``OutputName`` cell arrays (``model``, ``loop``, ``lft``), so
``ss(A, B, C, D, 'StateName', StateName, 'InputName', InputName, 'OutputName',
OutputName)`` rebuilds the system; ``lft`` adds ``BlockStructure`` (mussv form)
and ``Parameters``; ``mu`` holds one struct per axis with the NP, RS and RP
sweeps and worst cases. See robustlv.io.exports and robustlv.io.matlab.
"""

import argparse
import pathlib

from robustlv.data import load_case
from robustlv.io.exports import WHATS, export_variables
from robustlv.io.matlab import FORMATS, save_variables

EXAMPLES = """Examples:
  robustlv export cases/classic_lv T80 --what model --out T80_model.mat
  robustlv export cases/classic_lv T80 --what loop --axis pitch --out T80_pitch_loop.mat
  robustlv export cases/classic_lv T80 --what lft --axis lateral --out T80_lateral_lft.mat
  robustlv export cases/classic_lv T80 --what mu --format json --out T80_mu.json

In MATLAB:
  load T80_pitch_loop.mat
  L = ss(A, B, C, D, 'StateName', StateName, 'InputName', InputName, 'OutputName', OutputName);
  load T80_lateral_lft.mat
  M = ss(A, B, C, D);  bounds = mussv(freqresp(M, logspace(-1, 2, 200)), BlockStructure);
"""


def add_parser(sub):
    parser = sub.add_parser("export", help="a slice's model, broken loop, LFT or mu result as .mat or JSON",
                            description=__doc__, epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("slice", help="slice name, e.g. T80")
    parser.add_argument("--what", required=True, choices=WHATS,
                        help="model: the vehicle model; loop: a broken loop (--axis pitch|roll|yaw); lft: the "
                             "uncertain closed loop of an axis (--axis pitch|lateral); mu: the robustness sweeps")
    parser.add_argument("--axis", help="loop: the demand where the loop is broken (pitch, roll, yaw); lft: the "
                                       "analysis axis (pitch, lateral)")
    parser.add_argument("--format", choices=FORMATS, default=None,
                        help="mat (MATLAB 5, scipy.io) or json (default: from the suffix of --out, else mat)")
    parser.add_argument("--out", required=True, type=pathlib.Path, help="file to write")
    parser.set_defaults(run=run)


def run(args):
    file_format = args.format or ("json" if args.out.suffix.lower() == ".json" else "mat")
    dataset = load_case(args.case).slice(args.slice)
    variables = export_variables(dataset, args.what, args.axis)
    path = save_variables(args.out, variables, file_format)
    shape = (f": {len(variables['StateName'])} states, {len(variables['InputName'])} inputs, "
             f"{len(variables['OutputName'])} outputs" if "A" in variables else "")
    print(f"wrote {path} ({args.what} of {dataset.name}, {file_format}{shape})")
    return 0
