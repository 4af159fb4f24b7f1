#!/usr/bin/env python3
"""Runs result_model.lbr with `lbrm run` to a .mat and a .csv in a temporary folder and reads
both back with read_result_file (runtime/results/result_reader.cpp).
Usage: run_and_read.py LBRM READ_RESULT_FILE
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main(lbrm, reader):
    model = os.path.join(HERE, "result_model.lbr")
    with tempfile.TemporaryDirectory(prefix="lbrm_export_") as tmp:
        paths = [os.path.join(tmp, "run.mat"), os.path.join(tmp, "run.csv")]
        for path in paths:
            cmd = [lbrm, "run", model, "--stop-time", "2", "--intervals", "200", "-o", path]
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            if proc.returncode != 0:
                print(f"{' '.join(cmd)}: exit {proc.returncode}\n{proc.stdout}{proc.stderr}")
                return 1
        proc = subprocess.run([reader] + paths, capture_output=True, text=True, timeout=60)
        print(proc.stdout + proc.stderr, end="")
        return proc.returncode


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(64)
    sys.exit(main(sys.argv[1], sys.argv[2]))
