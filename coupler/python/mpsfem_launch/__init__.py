"""The mpsfem launcher: reads a case, starts the processes its scene needs, shows
progress, and stops everything cleanly when one of them fails."""
