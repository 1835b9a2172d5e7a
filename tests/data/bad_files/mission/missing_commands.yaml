name: missing_commands
duration: 10.0
commands:
