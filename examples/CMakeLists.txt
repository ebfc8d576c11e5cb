# The study pipelines are shell scripts composing the CLIs; their quick modes run as ctests
# (registered in tests/ when present).
