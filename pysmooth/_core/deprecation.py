"""Old import paths, kept for one release with a DeprecationWarning.

Version 0.3 moved the flat modules of 0.2 into subpackages (docs/design.md,
"the layout").  ``install(package, moved)`` registers, for each old module
name, a stand-in module in ``sys.modules`` whose attributes are looked up
lazily in the new places, each access warning once per name.  The stand-ins
are registered up front, so ``import pysmooth.spectrum`` finds the
stand-in and does not replace the top-level function of the same name.
"""

import importlib
import sys
import types
import warnings


class MovedModule(types.ModuleType):
    """A 0.2 module name whose contents now live elsewhere.

    ``targets`` lists the new modules to search, in order; ``renamed`` maps
    old attribute names to ``(module, new name)``."""

    def __init__(self, name, targets, renamed=None):
        super().__init__(name, f"Deprecated: moved to {', '.join(targets)}.")
        self.__dict__["targets"] = tuple(targets)
        self.__dict__["renamed"] = dict(renamed or {})

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        module_name, new_attr = self.renamed.get(attr, (None, attr))
        places = (module_name,) if module_name else self.targets
        for place in places:
            module = importlib.import_module(place)
            if hasattr(module, new_attr):
                warnings.warn(
                    f"{self.__name__}.{attr} is deprecated; use {place}.{new_attr} "
                    "(the old path goes away in the next release)",
                    DeprecationWarning,
                    stacklevel=2,
                )
                return getattr(module, new_attr)
        raise AttributeError(f"module {self.__name__!r} has no attribute {attr!r}")

    def __dir__(self):
        names = set()
        for place in self.targets:
            names.update(n for n in dir(importlib.import_module(place)) if not n.startswith("_"))
        return sorted(names | set(self.renamed))


def install(package, moved):
    """Register the stand-ins ``{old short name: MovedModule}`` under
    ``package`` and return them (for the package's ``__getattr__``)."""
    modules = {}
    for short, module in moved.items():
        full = f"{package}.{short}"
        sys.modules.setdefault(full, module)
        modules[short] = module
    return modules


def moved_attribute(package_name, modules, name):
    """The package-level ``__getattr__`` for old submodule names: the
    stand-in module, with a DeprecationWarning."""
    if name in modules:
        module = modules[name]
        warnings.warn(
            f"{package_name}.{name} is deprecated; use {', '.join(module.targets)} "
            "(the old path goes away in the next release)",
            DeprecationWarning,
            stacklevel=3,
        )
        return module
    raise AttributeError(f"module {package_name!r} has no attribute {name!r}")
