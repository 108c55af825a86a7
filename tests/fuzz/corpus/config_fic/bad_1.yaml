fic: {joint: {f: -1}}
