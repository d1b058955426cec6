"""Proves a Blender lane can fail: runs COMMAND and succeeds only if it exits non-zero *and*
its output shows the deliberate assertion failing inside Blender (not, say, a build error).

    expect_failure.py -- COMMAND...
"""
import subprocess
import sys

MARKER = "DELIBERATE-FAILURE-MARKER"


def main():
    command = sys.argv[sys.argv.index("--") + 1:]
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace")
    output = result.stdout
    print(output)
    ran_in_blender = "harness: Blender" in output
    if result.returncode == 0:
        print("expect_failure: the lane exited 0 although a test failed: the harness is broken")
        return 1
    if not ran_in_blender or MARKER not in output or "1 failed" not in output:
        print("expect_failure: the lane failed, but not because of the deliberate assertion")
        return 1
    print(f"expect_failure: the deliberate failure turned the lane red (exit code {result.returncode}), as it must")
    return 0


if __name__ == "__main__":
    sys.exit(main())
