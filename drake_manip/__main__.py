# `python -m drake_manip`: the command line.
from .cli import main_process

main_process()
