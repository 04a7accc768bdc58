# slosh_server: routes, job queue, workers, persistence (the service issue).
