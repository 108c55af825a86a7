parts: {seiko: /nonexistent.yaml}
