# fsmc-lab: one run = robot + task + controller + uncertainty + sim settings.
# `fsmc-lab run` composes this; override any key on the command line (`controller=fsmc2 sim.dt=0.00025`).
defaults:
  - config_schema
  - task: plane
  - robot: task_default      # the robot the task was written for (task.robot); pick another to override
  - controller: smc
  - uncertainty: mass30
  - sim: default
  - gain_set: default        # default: each controller's own file | tuned: conf/gains/tuned/CONTROLLER_TASK.yaml
  - optional gains: ${gain_set}/${controller}_${task}   # a named gain set on top of the controller's file
  - _self_

record: true                 # write recording.rrd (rerun) next to the metrics
draws: 1                     # Monte Carlo: the run's uncertainty draws (seeds uncertainty.seed, +1, ...), run as one batch
decimate: 1                  # control samples: the time series and the recording keep every K-th (metrics use all)
experiment: null             # set by experiment files (+experiment=NAME)
tags: []                     # labels, e.g. tags=[baseline,v2]; more later with `fsmc-lab tag RUN key=value`
objective: null              # tuning: the value a sweep minimizes (fsmc_lab/experiment/tuning.py; set by +experiment=tune_*)

# The sweeper: `fsmc-lab run` passes hydra/sweeper=fsmc_validated (the basic sweeper minus its serial
# re-validation: the CLI validated every job) unless the command line or the experiment picks one (the tuning
# experiments' optuna); a sweeper override here would outrank the experiments' own.
hydra:
  callbacks:
    fsmc_directory:            # lock the run/sweep directory; refuse one holding an earlier result (main process)
      _target_: fsmc_lab.experiment.directories.DirectoryGuard
    fsmc_progress:             # sweep progress bar and summary table (main process)
      _target_: fsmc_lab.experiment.progress.SweepProgress
    fsmc_outcome:              # which jobs failed: a sweep with failed jobs exits 1 after the summary
      _target_: fsmc_lab.experiment.sweeps.SweepOutcome
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  job:
    name: fsmc-lab
    chdir: false
