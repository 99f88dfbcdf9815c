"""The package's namespace is its API: every public name is in __all__, and every name there exists."""

import sys

import monovbi

public = {name for name in dir(monovbi) if not name.startswith("_")}
stray = sorted(public - set(monovbi.__all__))
missing = sorted(set(monovbi.__all__) - public)
if stray or missing:
    sys.exit(f"FAILED: public names not in __all__: {stray}; in __all__ but not defined: {missing}")
print(f"{len(public)} public names, all in __all__")
