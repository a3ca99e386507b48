# expect: 4: 'duration_s' = 'long' is not a number
root:
  idle:
    duration_s: long
