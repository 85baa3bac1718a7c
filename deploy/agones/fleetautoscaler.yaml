# Sizes the howl Fleet by free player slots: the players counter each server keeps, summed
# over the Fleet (capacity minus count).
apiVersion: autoscaling.agones.dev/v1
kind: FleetAutoscaler
metadata:
  name: howl
spec:
  fleetName: howl
  policy:
    type: Counter
    counter:
      key: players
      # Always one empty server's worth of free slots (16 = --max-players), so a group of
      # friends finds room without waiting for a pod to start.
      bufferSize: 16
      # Never below two servers, never above twenty.
      minCapacity: 32
      maxCapacity: 320
  sync:
    # The counters change with every join and leave; every 30 s is often enough to follow them
    # without churning pods.
    type: FixedInterval
    fixedInterval:
      seconds: 30
