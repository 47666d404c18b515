import os
import signal
import sys


def _end(signum, frame):
    """Ctrl-C at any moment: one line and exit code 130, at once (no exception that an
    import could swallow, no half-built object finalized on the way out)."""
    path = next((a.split("=", 1)[1] for a in sys.argv if a.startswith("--save=")), None)
    if "--save" in sys.argv[:-1]:
        path = sys.argv[sys.argv.index("--save") + 1]
    kept = (f"{path} may be incomplete" if path and os.path.exists(path)
            else "nothing was written")
    os.write(2, f"interrupted: {kept}\n".encode())
    os._exit(130)


if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
    signal.signal(signal.SIGINT, _end)
from .cli import main  # noqa: E402  (SciPy and scikit-fem, with Ctrl-C handled)

sys.exit(main())
