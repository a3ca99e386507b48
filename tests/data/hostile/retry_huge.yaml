# expect: 3: 'num_failures' = 1000000000
root:
  retry: {num_failures: 1000000000, child: {success: {}}}
