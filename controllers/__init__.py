"""The cell's control logic: it sees the plant only through the signal image and robot jobs."""
