# The partial method with its overlap indicator (docs/partial.md, "The overlap indicator"), given
# after config/benchmarks/partial.yaml, whose datasets it reads; the partial method only:
#
#   snakemake -c2 --configfile config/benchmarks/partial.yaml config/benchmarks/partial_indicator.yaml
#   python benchmarks/partial.py results/runs/partial_indicator/tables/pairs.csv \
#       --against results/runs/partial/tables/pairs.csv
datasets:
  faust_r_partial: {methods: [partial]}
  tosca_r_partial: {methods: [partial]}
partial: {indicator: 1}
