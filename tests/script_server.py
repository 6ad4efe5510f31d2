"""The test session's script server (helpers.run_scripts): one process that imports the scripts and the stack once
(a fresh interpreter spends 13 s on them on a 2-core CPU) and forks a child per script run, which is a process of its
own with its own state, exit code and stdout / stderr."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import traceback

from grasp_gym import GRASP_GYM_ROOT_DIR


def ask(request: dict) -> dict:
    """Send one request ({"cases", "env", "timeout", "parallel"}) to the session's server; returns its reply."""
    with _LOCK:
        return _ScriptServer.shared().ask(request)


_LOCK = threading.Lock()


class _ScriptServer:
    """The session's fork server: `python tests/script_server.py` reading one JSON request per line on stdin and writing
    one JSON reply per line to a pipe of its own (the imports may print on its stdout)."""

    _shared = None

    @classmethod
    def shared(cls):
        if cls._shared is None or cls._shared.process.poll() is not None:
            cls._shared = cls()
        return cls._shared

    def __init__(self):
        read_end, write_end = os.pipe()
        self.log = tempfile.TemporaryFile(mode="w+")
        self.process = subprocess.Popen(
            [sys.executable, __file__, str(write_end)],
            stdin=subprocess.PIPE,
            stdout=self.log,
            stderr=self.log,
            cwd=GRASP_GYM_ROOT_DIR,
            pass_fds=[write_end],
            text=True,
        )
        os.close(write_end)
        self.replies = os.fdopen(read_end)

    def ask(self, request):
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        line = self.replies.readline()
        if not line:
            self.log.seek(0)
            raise RuntimeError(f"the script server died: {self.log.read()[-3000:]}")
        return json.loads(line)


def _serve(reply_fd):
    """The server's loop; returns (an exit code) only in a forked child, which then exits as a script would."""
    import importlib.util
    import signal
    import time

    import rsl_rl.runners  # noqa: F401  (the heavy imports every script makes, done once here)

    import grasp_gym.envs  # noqa: F401
    from grasp_gym.registry import task_registry  # noqa: F401

    mains, replies = {}, os.fdopen(reply_fd, "w")
    for line in sys.stdin:
        request = json.loads(line)
        cases, results, running, timed_out = request["cases"], {}, {}, None
        deadline = time.monotonic() + request["timeout"]
        tmp = tempfile.mkdtemp()
        for script, *_ in cases:
            if script not in mains:
                spec = importlib.util.spec_from_file_location(f"script_{script[:-3]}", f"scripts/{script}")
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                mains[script] = module.main
        pending = list(enumerate(cases))
        while (pending or running) and timed_out is None:
            while pending and len(running) < request["parallel"]:
                i, (script, *args) = pending.pop(0)
                sys.stdout.flush()
                sys.stderr.flush()
                pid = os.fork()
                if pid == 0:
                    replies.close()
                    return _run_child(mains[script], script, args, request["env"], os.path.join(tmp, str(i)))
                running[pid] = i
            pid, status = os.waitpid(-1, os.WNOHANG)
            if pid in running:
                i = running.pop(pid)
                results[i] = [os.waitstatus_to_exitcode(status), *_read_outputs(os.path.join(tmp, str(i)))]
            elif time.monotonic() > deadline:
                timed_out = " ".join(cases[next(iter(running.values()))])
                for pid in running:
                    os.killpg(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
            else:
                time.sleep(0.02)
        shutil.rmtree(tmp)
        replies.write(json.dumps({"results": [results[i] for i in sorted(results)], "timed_out": timed_out}) + "\n")
        replies.flush()
    return None


def _run_child(main, script, args, environ, prefix):
    """In the forked child: its own process group, environment, stdin and output files; runs the script's main."""
    os.setpgid(0, 0)
    os.environ.clear()
    os.environ.update(environ)
    for fd, name, flags in (
        (0, os.devnull, os.O_RDONLY),
        (1, prefix + ".out", os.O_WRONLY | os.O_CREAT),
        (2, prefix + ".err", os.O_WRONLY | os.O_CREAT),
    ):
        target = os.open(name, flags)
        os.dup2(target, fd)
        os.close(target)
    sys.argv = [script, *args]
    try:
        return main(args)
    except SystemExit as exit_:  # argparse's errors, sys.exit(message)
        if isinstance(exit_.code, str):
            print(exit_.code, file=sys.stderr)
        return exit_.code if isinstance(exit_.code, int) else int(exit_.code is not None)
    except BaseException:
        traceback.print_exc()
        return 1


def _read_outputs(prefix):
    outputs = []
    for name in (".out", ".err"):
        with open(prefix + name, errors="replace") as f:
            outputs.append(f.read())
    return outputs


if __name__ == "__main__":
    sys.exit(_serve(int(sys.argv[1])))
