"""python3 check_installed_import.py PREFIX: imports activesense and its submodules and fails unless
the package imported is the one installed under PREFIX (run with PYTHONPATH set to its package
folder; run_installed_import.cmake does)."""
import os
import sys

import activesense
import activesense.estimation
import activesense.vision

where = os.path.realpath(activesense.__file__)
if not where.startswith(os.path.realpath(sys.argv[1]) + os.sep):
    sys.exit("activesense was imported from " + where + ", not from the prefix " + sys.argv[1])
print("activesense", activesense.__version__, "imported from", where)
