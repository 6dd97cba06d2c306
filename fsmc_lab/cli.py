"""Command-line interface (placeholder until the experiment layer lands)."""

import typer

app = typer.Typer(help="fsmc-lab: fuzzy sliding mode force/position control experiments.")


@app.callback()
def _root() -> None:
    """fsmc-lab."""


def main() -> None:
    app()
