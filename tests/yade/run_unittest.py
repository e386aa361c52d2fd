# Run one unittest module of a folder under YADE: yade -n -x run_unittest.py FOLDER test_cases [Class.test]
# Exits non-zero when a test fails, so ctest sees the result. Each test's time is printed after it
# (the test command has a time budget: the slow ones are seen in ctest's log).
import os
import sys
import time
import unittest


class TimedResult(unittest.TextTestResult):
    def startTest(self, test):
        self._t0 = time.time()
        super().startTest(test)

    def stopTest(self, test):
        super().stopTest(test)
        self.stream.writeln('    (%.1f s)' % (time.time() - self._t0))


folder, name = sys.argv[1], '.'.join(sys.argv[2:])
sys.path.insert(0, os.path.abspath(folder))
suite = unittest.defaultTestLoader.loadTestsFromName(name)
result = unittest.TextTestRunner(verbosity=2, resultclass=TimedResult).run(suite)
os._exit(0 if result.wasSuccessful() else 1)
