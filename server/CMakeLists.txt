# server/: the hilbench CLI (filled in by the integration work)
