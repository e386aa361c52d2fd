# Run one unittest module of this folder under YADE: yade -n -x run_unittest.py test_cases
# Exits non-zero when a test fails, so ctest sees the result.
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
name = sys.argv[-1]
suite = unittest.defaultTestLoader.loadTestsFromName(name)
result = unittest.TextTestRunner(verbosity=2).run(suite)
os._exit(0 if result.wasSuccessful() else 1)
