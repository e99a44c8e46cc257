"""Command-line interface: ``icedem --help``."""

import argparse
import sys

from . import __version__, plugin_path


def main(argv=None):
    parser = argparse.ArgumentParser(prog="icedem", description="ICEDEM tools")
    parser.add_argument("--version", action="version", version=f"icedem {__version__}")
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("plugin", help="print the path of icedemplugin.so")
    args = parser.parse_args(argv)
    if args.command == "plugin":
        print(plugin_path())
        return 0
    parser.print_help()
    return 0


if __name__ == "__main__":
    sys.exit(main())
