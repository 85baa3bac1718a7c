# One howl-server GameServer, to try the image by hand before running a Fleet:
#   kubectl apply -f deploy/agones/gameserver.yaml
#   kubectl get gameservers   # ADDRESS and PORT are where players connect
# fleet.yaml carries the same spec as its template; change both together.
apiVersion: agones.dev/v1
kind: GameServer
metadata:
  name: howl-single  # apply needs a fixed name; delete it when done: kubectl delete gs howl-single
spec:
  ports:
    # Players reach the node's port, which Agones picks (Dynamic) so many servers share a node;
    # inside the pod the server always listens on 7777, the image's EXPOSE and the --port below.
    - name: default
      portPolicy: Dynamic
      containerPort: 7777
      protocol: UDP  # ENet runs over UDP only
  health:
    # howl-server pings /health every 2 s from its tick loop, so a hung loop stops the pings.
    # Three missed 5 s periods (15 s) mark the GameServer Unhealthy and the Fleet replaces it;
    # a single slow tick or a garbage-collection pause on the node does not.
    initialDelaySeconds: 5  # the level loads in well under a second
    periodSeconds: 5
    failureThreshold: 3
  # The server sets this counter to its player count whenever a player joins or leaves
  # (--agones-player-counter). Its capacity is --max-players, so the autoscaler's view of free
  # slots matches what the server admits.
  counters:
    players:
      count: 0
      capacity: 16
  template:
    spec:
      # On SIGTERM the server tells its clients (0.3 s), sends Shutdown and waits at most 2 s for
      # the queued SDK calls (plus up to 1.5 s for one in flight): well inside 15 s.
      terminationGracePeriodSeconds: 15
      containers:
        - name: howl-server
          image: howl-server:latest  # the Dockerfile at the repository root; push it to your registry
          # Flags as in the README. AGONES_SDK_HTTP_PORT, which Agones sets in the container, turns
          # the Agones client on; --rounds ends the session after 10 rounds (and the last
          # intermission), the server sends Shutdown and Agones replaces it with a fresh one.
          args: ["--port", "7777", "--max-players", "16", "--rounds", "10"]
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            # No CPU limit: CFS throttling would stall ticks. Memory is bounded by the level and
            # 16 players; the limit only catches a leak.
            limits:
              memory: 256Mi
          securityContext:
            runAsNonRoot: true
            runAsUser: 10001  # the image's user
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true  # it writes nothing unless --match-log is given
            capabilities:
              drop: ["ALL"]
