system: /nonexistent/bimanual.yaml
