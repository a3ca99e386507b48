# expect: 3: 'num_failures' = 0
root:
  retry: {num_failures: 0, child: {success: {}}}
