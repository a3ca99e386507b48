# expect: 3: 'behavior' = 'BX' is not allowed | did you mean
root:
  swing: {behavior: BX}
