seiko: [1, 2]
