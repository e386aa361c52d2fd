# Run one unittest module of a folder under YADE: yade -n -x run_unittest.py FOLDER test_cases [Class.test]
# Exits non-zero when a test fails, so ctest sees the result.
import os
import sys
import unittest

folder, name = sys.argv[1], '.'.join(sys.argv[2:])
sys.path.insert(0, os.path.abspath(folder))
suite = unittest.defaultTestLoader.loadTestsFromName(name)
result = unittest.TextTestRunner(verbosity=2).run(suite)
os._exit(0 if result.wasSuccessful() else 1)
