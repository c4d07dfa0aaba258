"""The foundation: units, one-line errors, where the shipped data lives, the Table type the commands print."""
