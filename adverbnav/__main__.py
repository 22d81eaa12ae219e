from adverbnav.cli import run

run()
