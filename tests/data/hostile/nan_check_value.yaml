# expect: 3: 'value' = .nan is not a finite number
root:
  check: {key: /mission/bar, op: '>=', value: .nan}
