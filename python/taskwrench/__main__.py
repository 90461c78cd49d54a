import sys

try:
    from taskwrench.cli import main
except KeyboardInterrupt:
    # Ctrl-C while numpy and the native module load: one line, like every other interruption.
    print("taskwrench: interrupted", file=sys.stderr)
    sys.exit(130)

sys.exit(main())
