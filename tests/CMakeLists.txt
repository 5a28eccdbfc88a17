# tests: owned by the harness work
