"""Master surfaces shipped with confiner (built by ``make surfaces``; none yet)."""
