# expect: 3: 'duration_s' = .nan is not a finite number
root:
  timeout: {duration_s: .nan, child: {success: {}}}
