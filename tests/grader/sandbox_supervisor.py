"""The supervisor: the first process of every sandboxed run (sandbox.py starts it).

    python3 -I -S sandbox_supervisor.py STATUS_FD GATE_FD LIMITS SCOPE PROGRAM [ARGS...]

It forks PROGRAM with LIMITS set ("resource:soft:hard,..."), and writes to STATUS_FD how
PROGRAM ended ("exit 0", "exit -11" for SIGSEGV): bwrap's own exit status cannot tell
"killed by signal 11" from "exit 139". It is a child subreaper: every orphan the program
leaves (a daemon, a child that ignores SIGTERM and left the process group) becomes its
child, and it kills them all before it exits. SIGTERM (the grader's wall-time limit, or the
grader's death) kills the program and then the rest. With STATUS_FD -1 and no limits it
stands around bwrap, reaping what bwrap leaves behind (its namespace's init outlives the
bwrap process, and the machine's own init may never reap it).

GATE_FD (-1: none) is a pipe it reads one byte from before it forks: the grader moves it into
the run's cgroup first (sandbox_cgroup.py), so that everything the program starts is born there.

SCOPE says how the rest is killed: "group": the grader kills the run's cgroup once this
process has ended, so it only kills its children once and goes; "children" walks /proc for its
children until none is left; "user" first
sends SIGKILL to every process its user may signal in its pid namespace (kill(-1)), which a
fork bomb cannot outrun, as a /proc walk under load once could not for minutes. sandbox.py
gives "user" only where that is the sandbox's own: inside bwrap's pid namespace, or as the
sandbox's dedicated user in the user mode; never as root or as the grader's own user.

It runs as the sandbox's user, inside bwrap's view: stdlib only, nothing from the grader.
"""
import os
import signal
import sys
import time

PR_SET_PDEATHSIG, PR_SET_CHILD_SUBREAPER = 1, 36


def main():
    status_fd, gate_fd, limits, scope = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
    argv = sys.argv[5:]
    everything_of_this_user = scope == "user" and os.geteuid() != 0
    if status_fd >= 0:
        os.set_inheritable(status_fd, False)  # the program must not forge the report
    if gate_fd >= 0:
        opened = os.read(gate_fd, 1)  # the grader has put us in the run's cgroup
        os.close(gate_fd)
        if not opened:
            sys.exit(125)  # the grader went away before it let us start

    def say(text):
        if status_fd >= 0:
            try:
                os.write(status_fd, (text + "\n").encode())
            except OSError:
                pass

    try:
        import ctypes
        prctl = ctypes.CDLL(None, use_errno=True).prctl
        prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
        prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)  # the grader died: clean up
    except (ImportError, OSError, AttributeError):
        prctl = None
    program = 0

    def stop(signum, frame):
        if program:
            try:
                os.kill(program, signal.SIGKILL)
            except OSError:
                pass

    signal.signal(signal.SIGTERM, stop)  # before the fork: no moment without it
    program = os.fork()
    if program == 0:
        start(argv, limits, prctl, say)
    say(f"started {program}")
    while True:
        try:
            done, status = os.waitpid(-1, 0)  # also reaps orphans that came to us
        except ChildProcessError:
            break
        if done == program:
            say(f"exit {os.waitstatus_to_exitcode(status)}")
            break
    kill_all_children(everything_of_this_user, once=scope == "group")
    import resource  # bwrap's exit status carries no usage of the tree: report it here
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    say(f"usage {usage.ru_utime + usage.ru_stime:f} {usage.ru_maxrss}")


def start(argv, limits, prctl, say):
    """In the forked child: set the limits, restore the signals, become the program."""
    try:
        import resource
        for item in filter(None, limits.split(",")):
            which, soft, hard = (int(x) for x in item.split(":"))
            ceiling = resource.getrlimit(which)[1]
            if ceiling != resource.RLIM_INFINITY:  # never above what we were given
                soft, hard = min(soft, ceiling), min(hard, ceiling)
            resource.setrlimit(which, (soft, hard))
        for number in (signal.SIGPIPE, signal.SIGXFSZ, signal.SIGXCPU, signal.SIGTERM, signal.SIGINT):
            signal.signal(number, signal.SIG_DFL)  # Python ignores some, and exec keeps what is ignored
        if prctl:
            prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        os.execvp(argv[0], argv)
    except BaseException as error:  # noqa: B902 -- whatever it is, the child must not return
        say("exec-error " + str(getattr(error, "strerror", None) or error))
    os._exit(127)


def children():
    found = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                with open(f"/proc/{name}/stat", "rb") as file:
                    text = file.read()
            except OSError:
                continue
            if int(text[text.rindex(b")") + 2:].split()[1]) == os.getpid():  # field 4: the parent
                found.append(int(name))
    return found


def kill_all_children(everything_of_this_user: bool = False, once: bool = False):
    """SIGKILL every child until none is left; their children come to us as they die.
    `once`: one round, what is left the cgroup's kill ends."""
    if everything_of_this_user:
        for _ in range(1000):  # each call reaches all at once; new children of the dying are few
            try:
                os.kill(-1, signal.SIGKILL)  # not ourselves: kill(-1) spares the caller
            except ProcessLookupError:
                break  # nothing left that this user may signal
            except OSError:
                break
            _reap()
    while True:
        kids = children()
        for kid in kids:
            try:
                os.kill(kid, signal.SIGKILL)
            except OSError:
                pass
        try:
            done, _ = os.waitpid(-1, 0 if kids else os.WNOHANG)
            while done:
                done, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if once:
            return
        if not kids:
            time.sleep(0.01)


def _reap():
    try:
        while os.waitpid(-1, os.WNOHANG)[0]:
            pass
    except ChildProcessError:
        pass


if __name__ == "__main__":
    main()
