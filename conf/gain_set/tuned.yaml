# @package _global_
# The gains an Optuna study chose for this controller on this task (conf/gains/tuned/CONTROLLER_TASK.yaml).
# Refused for a controller/task pair without such a file: the papers' controllers keep their gains.
gain_set: tuned
