$schema: "https://json-schema.org/draft/2020-12/schema"
description: Study configuration (config.yaml). Case-level keys are checked again, with the
  allowed ranges, by the solver itself before any job runs.
type: object
additionalProperties: false
properties:
  fidelity:
    type: string
    enum: [smoke, quick, paper]
  fidelities:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        h_tip: {type: number, exclusiveMinimum: 0}
        num: {type: integer, minimum: 1}
      required: [h_tip, num]
  jcurves:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        base: {type: object}
        grid:
          type: object
          additionalProperties: {type: array, minItems: 1}
      required: [base]
required: [fidelity, jcurves]
