# expect: 2: unknown node type 'a\nb'
root: {"a\nb": {}}
