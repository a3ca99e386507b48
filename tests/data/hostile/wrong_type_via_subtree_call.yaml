# expect: 6: 'duration_s' = [1] is not a number
subtrees:
  pause:
    params: {wait: 1.0}
    root: {idle: {duration_s: $wait}}
root: {pause: {wait: [1]}}
