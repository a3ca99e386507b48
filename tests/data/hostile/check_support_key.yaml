# expect: 2: '/state/support' holds a support
root: {check: {key: /state/support, op: '==', value: 1}}
