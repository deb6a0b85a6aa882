"""racas bench: settings x policies x seeds, with the paper's statistics, plots and scale-out."""
