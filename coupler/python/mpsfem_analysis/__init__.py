"""Studies, figures and analyses of mpsfem runs: the coupling and wave studies, the wave benchmark, the plots of a
run, the figures of merit of a coupled recording and the packing of runs for the repository. They start runs
through the launcher (mpsfem_launch) and read what the runs wrote; none of them is needed to run a case."""
