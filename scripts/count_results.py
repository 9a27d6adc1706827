#!/usr/bin/python3
"""Counts the test cases of the JUnit result files under a folder (scripts/test.sh and
scripts/test_arm64.sh), prints each failure (and, with --show-skipped, each skipped case with its
reason), then the closing line(s), and exits 1 if a case failed or none passed.

  count_results.py RESULTS [--label arm64] [--run-status N] [--show-skipped]
                   [--skipped-line PREFIX]

--run-status: the exit status of the runner that wrote the files; non-zero with no failed case
counts as one failure. Closing line: "N passed, N failed, N skipped", or with --skipped-line
PREFIX the two lines "PREFIX: N skipped" and "N passed, N failed".
"""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET

parser = argparse.ArgumentParser()
parser.add_argument("results")
parser.add_argument("--label", default="", help="word after FAILED / skipped in each line")
parser.add_argument("--run-status", type=int, default=0)
parser.add_argument("--show-skipped", action="store_true")
parser.add_argument("--skipped-line", default="")
args = parser.parse_args()
label = f" {args.label}" if args.label else ""

passed = failed = skipped = 0
files = sorted(glob.glob(os.path.join(args.results, "**", "*.xml"), recursive=True))
# gtest-*.xml: one per gtest binary. A rostest leaves rosunit-*.xml (the cases of its test
# node) and rostest-*.xml (one case per <test> of the launch file: did the node run and pass),
# so each rostest counts its node's cases plus one.
for path in files:
    name = os.path.relpath(path, args.results)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        failed += 1
        print(f"FAILED{label} {name}: unreadable result file ({error})")
        continue
    for case in root.iter("testcase"):
        case_name = f"{case.get('classname', '')}.{case.get('name', '')}".strip(".")
        problems = case.findall("failure") + case.findall("error")
        if problems:
            failed += 1
            text = (problems[0].get("message") or "") + "\n" + (problems[0].text or "")
            print(f"FAILED{label} {name}: {case_name}\n    " + text.strip()[:3000].replace("\n", "\n    "))
        elif (case.find("skipped") is not None or case.get("status") == "notrun"
              or case.get("result") == "skipped"):
            skipped += 1
            if args.show_skipped:
                message = case.find("skipped")
                reason = (message.get("message") or "").strip() if message is not None else ""
                print(f"skipped{label} {case_name}" + (f": {reason[:200]}" if reason else ""))
        else:
            passed += 1
print(f"{len(files)} result files")
if args.run_status != 0 and failed == 0:
    failed += 1
    print("FAILED the test runner itself (see above)")
if args.skipped_line:
    print(f"{args.skipped_line}: {skipped} skipped")
    print(f"{passed} passed, {failed} failed")
else:
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
sys.exit(1 if failed or passed == 0 else 0)
