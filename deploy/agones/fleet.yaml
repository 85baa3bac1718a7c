# A Fleet of howl-server GameServers; fleetautoscaler.yaml sizes it by free player slots.
#   kubectl apply -f deploy/agones/
# The GameServer template is gameserver.yaml's spec; change both together.
apiVersion: agones.dev/v1
kind: Fleet
metadata:
  name: howl
spec:
  # A starting size; the FleetAutoscaler takes over once applied.
  replicas: 2
  # Packed fills nodes before using new ones, so a cloud cluster can scale nodes down.
  scheduling: Packed
  # Players join Ready servers directly (howl has no matchmaker, so nothing marks a server
  # Allocated). When the Fleet shrinks, remove the servers with the most free slots first.
  priorities:
    - type: Counter
      key: players
      order: Descending
  strategy:
    # A new image replaces servers a quarter at a time; players on a replaced server are told
    # the server is shutting down.
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 25%
      maxUnavailable: 25%
  template:
    spec:
      ports:
        - name: default
          portPolicy: Dynamic  # Agones picks the node port; the container listens on 7777
          containerPort: 7777
          protocol: UDP
      health:
        # Pings every 2 s from the tick loop; 3 missed 5 s periods mark a server Unhealthy.
        initialDelaySeconds: 5
        periodSeconds: 5
        failureThreshold: 3
      counters:
        players:
          count: 0
          capacity: 16  # = --max-players
      template:
        spec:
          # SIGTERM: clients told, Shutdown sent, the SDK queue drained within about 4 s.
          terminationGracePeriodSeconds: 15
          containers:
            - name: howl-server
              image: howl-server:latest  # the Dockerfile at the repository root, from your registry
              # A session is 10 rounds; then the server sends Shutdown and the Fleet starts a
              # fresh one.
              args: ["--port", "7777", "--max-players", "16", "--rounds", "10"]
              resources:
                requests:
                  cpu: 250m
                  memory: 64Mi
                limits:
                  memory: 256Mi  # no CPU limit: throttling would stall ticks
              securityContext:
                runAsNonRoot: true
                runAsUser: 10001
                allowPrivilegeEscalation: false
                readOnlyRootFilesystem: true
                capabilities:
                  drop: ["ALL"]
