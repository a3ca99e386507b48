# expect: 2: 'timeout_s' = -1
root: {release: {kind: BR, timeout_s: -1}}
