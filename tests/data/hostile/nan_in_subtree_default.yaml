# expect: 4: 'wait_s' = .nan
subtrees:
  pause:
    params: {wait_s: .nan}
    root: {idle: {duration_s: $wait_s}}
root: {pause: {}}
