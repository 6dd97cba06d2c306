# @package _global_
# Each controller with the gains of its own file (conf/controller/NAME.yaml): the papers' gains, the baselines' defaults.
gain_set: default
