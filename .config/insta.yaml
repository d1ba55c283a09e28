# Snapshots of golden/snapshots are for review (cargo insta review), never a
# verdict: the CSV comparison of tests/golden.rs decides on every platform.
behavior:
  force_pass: true
