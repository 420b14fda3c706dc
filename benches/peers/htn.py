#!/usr/bin/env python3
"""Solves an HDDL task (from `hipawo export-pddl`) with Aries through unified-planning;
prints the number of primitive actions of the plan, exits 1 if there is none.

    htn.py domain.hddl problem.hddl
"""

import sys

from unified_planning.io import PDDLReader
from unified_planning.shortcuts import OneshotPlanner, get_environment


def main():
    get_environment().credits_stream = None
    problem = PDDLReader().parse_problem(sys.argv[1], sys.argv[2])
    with OneshotPlanner(name="aries") as planner:
        result = planner.solve(problem)
    if result.plan is None:
        print(result.status, file=sys.stderr)
        sys.exit(1)
    plan = result.plan.action_plan if hasattr(result.plan, "action_plan") else result.plan
    for a in plan.actions:
        print(a)


if __name__ == "__main__":
    main()
