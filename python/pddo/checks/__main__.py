"""``python -m pddo.checks heat|fipy|skfem SCENE ...`` (``pddo.checks.heat``) and
``python -m pddo.checks openfoam SCENE ...`` (``pddo.checks.openfoam``): what
``pddo crosscheck`` runs (src/crosscheck.rs)."""

from __future__ import annotations

import sys


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["openfoam"]:
        from .openfoam import main as openfoam

        return openfoam(argv[1:])
    from .heat import main as heat

    return heat(argv)


if __name__ == "__main__":
    sys.exit(main())
