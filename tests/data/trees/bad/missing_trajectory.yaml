# expect: 3: trajectory '
root:
  swing: {behavior: BF, trajectory: no_such_plan.csv}
