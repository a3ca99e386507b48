# expect: 2: unknown node type '\x1b[2J'
root: {"\e[2J": {}}
