"""Master surfaces shipped with confiner (built by ``make surfaces`` from data/surfaces/*.toml)."""
