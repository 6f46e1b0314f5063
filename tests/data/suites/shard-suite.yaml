# A small suite for the campaign test (tests/campaign/campaign_test.sh): one scenario × 3 seeds
# of a second or two (the test sets duration_s), one run per shard of 3. Not a figure of docs/.
name: shard-suite
title: "Campaign test: a suite in shards"
seeds: 3
scenarios:
  - {name: regulate, file: regulate}
columns:
  - {metric: undetected, reduce: sum, stats: [sum], title: "frames without detection"}
  - {metric: lost_marker_s, stats: [max], title: "lost in all [s]"}
  - {metric: transitions, title: "what happened"}
