# expect: 3: unknown controller 'pid' | did you mean 'pd'
root:
  swing: {behavior: BF, controller: pid}
