"""`robodyn import-urdf`: a URDF serial chain as a robot file."""
from __future__ import annotations

import sys
from pathlib import Path

from .common import UserError, write_files

ANGLE_TOLERANCE_TEXT = "1e-12"     # robodyn.robot.urdf_xml.ANGLE_TOLERANCE (imported lazily)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "import-urdf", help="convert a URDF serial chain to a robot file (modified DH)",
        description="Convert the serial chain of a URDF file to an equivalent robot file: "
                    "modified DH rows on the joint axes, fixed joints merged into their links, "
                    "gravity (0, 0, -9.81) of the URDF root frame expressed in frame 0.")
    p.add_argument("urdf", help="the URDF file to convert (lengths in m, masses in kg)")
    p.add_argument("-o", "--output", metavar="OUT.yaml",
                   help="robot file to write (default: standard output)")
    p.add_argument("--tip", metavar="LINK",
                   help="the link the chain ends at (needed for trees, e.g. an arm with a gripper)")
    p.add_argument("--angle-tolerance", type=float, default=None, metavar="RAD",
                   help="read origin angles this close to a multiple of pi/2 (rad) as that "
                        f"multiple (default {ANGLE_TOLERANCE_TEXT}: only pi/2 written with 12 or "
                        "more digits; 0 turns it off; 1e-5 for files that write pi/2 as 1.5708)")
    p.add_argument("--no-triangle-inequality", dest="triangle_inequality", action="store_false",
                   help="accept link inertias that break the triangle inequality (identified "
                        "parameters); the robot file then says validate: {triangle_inequality: "
                        "false}")
    p.set_defaults(run=cmd_import_urdf)


def cmd_import_urdf(args) -> int:
    from ..robot.parse import RobotFileError, loads
    from ..robot.urdf import load_urdf
    from ..robot.urdf_xml import ANGLE_TOLERANCE
    from ..robot.write import RobotWriteError, robot_to_yaml

    out = Path(args.output) if args.output else None
    if out is not None:
        if out.is_dir():
            raise UserError(f"-o {out}: is a directory; give a file name")
        if not out.parent.exists():
            raise UserError(f"-o {out}: folder {out.parent} does not exist")
    if args.angle_tolerance is None:
        args.angle_tolerance = ANGLE_TOLERANCE
    try:
        if not 0 <= args.angle_tolerance < 0.1:
            raise UserError(f"--angle-tolerance {args.angle_tolerance}: expected a small "
                            "angle in radians (0 to 0.1)")
        robot = load_urdf(args.urdf, tip=args.tip, angle_tolerance=args.angle_tolerance,
                          triangle_inequality=args.triangle_inequality)
        header = (f"Converted by robodyn import-urdf from {args.urdf}"
                  + (f" (chain from the root to link {args.tip})" if args.tip else "")
                  + ".\nModified DH frames on the URDF joint axes; gravity of the URDF root "
                    "frame expressed in frame 0.")
        text = robot_to_yaml(robot, header=header)
        loads(text, source=str(out) if out else "<import-urdf>")     # what we write must read back
    except (RobotFileError, RobotWriteError) as exc:
        raise UserError(str(exc)) from None
    if out is None:
        sys.stdout.write(text)
        return 0
    write_files(out.parent, {out.name: text})          # all or nothing
    kinds = "".join("R" if j.type == "revolute" else "P" for j in robot.joints)
    print(f"wrote {out}: {robot.name}, {robot.n} joints ({kinds})", file=sys.stderr)
    return 0
