"""Optional dependencies, imported where they are used: a missing one is a
one-line ImportError naming the extra that installs it."""

import importlib

DISTRIBUTION = "pysmooth-mesh"


def require(module, extra):
    """``importlib.import_module(module)``, or an ImportError saying which
    extra of pysmooth installs it (``pip install "pysmooth-mesh[extra]"``)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(
            f"this needs {module.split('.')[0]}, which is not installed: "
            f'pip install "{DISTRIBUTION}[{extra}]"'
        ) from None
