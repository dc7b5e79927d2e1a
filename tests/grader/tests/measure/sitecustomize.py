"""Records each grader process's own peak memory, for test_hostile_batch.py.

Python imports sitecustomize at start-up from PYTHONPATH: the batch test puts this folder
there, so the top `grade --batch` process and the `grade.py --submission` process it starts
per submission each write, at exit, their resource.getrusage(RUSAGE_SELF) and
(RUSAGE_CHILDREN) peak resident sets to $CAUSTIC_RUSAGE_DIR/<pid>.json. Nothing else is
touched: without that variable it does nothing, and the sandbox's own python runs with -I -S
(no PYTHONPATH, no site), so submission code never sees it.
"""
import os
import sys

if os.environ.get("CAUSTIC_RUSAGE_DIR") and sys.argv and sys.argv[0].endswith("grade.py"):
    import atexit
    import json
    import resource

    def _record():
        own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
        path = os.path.join(os.environ["CAUSTIC_RUSAGE_DIR"], f"{os.getpid()}.json")
        with open(path, "w") as out:  # ru_maxrss is in KiB on Linux
            json.dump({"argv": sys.argv[1:], "selfMaxRssKiB": own.ru_maxrss, "childrenMaxRssKiB": children.ru_maxrss,
                       "selfCpu": own.ru_utime + own.ru_stime, "childrenCpu": children.ru_utime + children.ru_stime},
                      out)

    atexit.register(_record)
