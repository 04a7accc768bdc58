// Job document tests: written with the job parser.
