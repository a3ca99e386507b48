version: 1
description: café
