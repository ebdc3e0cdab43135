"""What the CLI test scripts share: a check that records a failure and goes on, so one run reports every failure,
and a fresh folder for each case."""
import os
import shutil

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def fresh_folder(parent, name):
    """PARENT/NAME, emptied if it was there."""
    folder = os.path.join(parent, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    return folder
