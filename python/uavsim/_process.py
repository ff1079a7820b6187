"""Child processes for SimGrid simulations: SimGrid allows one engine per process (a second Engine in the
same process keeps the first one's clock and static state), so each simulation runs in a fork of the
caller, as each run of a `uavsim sweep` is a process of its own. What the child returns or raises comes back
pickled through a pipe; an exception keeps its type and message, and its traceback in the child becomes the
__cause__ of the exception raised here."""

import os
import pickle
import signal
import sys
import traceback

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


class RemoteTraceback(Exception):
    """The traceback of an exception raised in a simulation's process: the __cause__ of the exception
    run() or an Env raises in yours."""

    def __init__(self, text):
        super().__init__(text)
        self.text = text

    def __str__(self):
        return "\n\n" + self.text.rstrip("\n")


def portable(error):
    """ERROR if it survives pickling, else a RuntimeError that names its type and message."""
    try:
        pickle.loads(pickle.dumps(error))
        return error
    except Exception:
        return RuntimeError(f"{type(error).__name__}: {error}")


def error_payload(error):
    """What a child sends for ERROR: the exception and, when any frame of its traceback is the user's code
    (a Python policy's), the traceback's text; bad input raised by the library alone needs none."""
    frames = traceback.extract_tb(error.__traceback__)
    users = any(not os.path.abspath(f.filename).startswith(_PACKAGE_DIR) for f in frames)
    text = "".join(traceback.format_exception(type(error), error, error.__traceback__)) if users else None
    return ("error", portable(error), text)


def raise_payload(payload):
    """Raises what error_payload() described."""
    _, error, text = payload
    if text is None:
        raise error.with_traceback(None)
    raise error from RemoteTraceback("Traceback in the simulation's process:\n" + text)


def _flush():
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:
            pass


def fork(child):
    """Forks; the child runs CHILD() and exits (os._exit: none of the parent's exit handlers run twice) with
    status 0, or 1 if it raised. Returns the child's pid."""
    _flush()  # what the parent buffered must not be written twice
    pid = os.fork()
    if pid == 0:
        status = 1
        try:
            signal.signal(signal.SIGINT, signal.SIG_DFL)  # the parent handles Ctrl-C and ends the child
            child()
            status = 0
        except BaseException:
            pass
        finally:
            _flush()
            os._exit(status)
    return pid


def describe_status(status):
    if os.WIFSIGNALED(status):
        return f"killed by signal {os.WTERMSIG(status)} ({signal.Signals(os.WTERMSIG(status)).name})"
    return f"with exit status {os.WEXITSTATUS(status)}"


def call_in_child(target):
    """TARGET() in a child process: its result, or its exception raised here."""
    read_fd, write_fd = os.pipe()

    def child():
        os.close(read_fd)
        try:
            payload = ("ok", target())
        except BaseException as error:
            payload = error_payload(error)
        with os.fdopen(write_fd, "wb") as out:
            out.write(pickle.dumps(payload))
        if payload[0] != "ok":
            raise SystemExit(1)

    pid = fork(child)
    os.close(write_fd)
    try:
        with os.fdopen(read_fd, "rb") as pipe:
            data = pipe.read()
    except BaseException:  # Ctrl-C while the child runs: it goes too
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        raise
    _, status = os.waitpid(pid, 0)
    if not data:
        raise RuntimeError(f"the simulation's process ended {describe_status(status)} before it finished")
    payload = pickle.loads(data)
    if payload[0] == "ok":
        return payload[1]
    raise_payload(payload)
