# expect: 4: 'duration_s' = -1
root:
  timeout:
    duration_s: -1
    child: {idle: {duration_s: 1}}
