"""``python -m hfwr.cli``: the same entry point as the ``hfwr`` script."""

from hfwr.cli import main

if __name__ == "__main__":
    main()
