# expect: 2: unknown node type '__class__'
root: {__class__: {}}
