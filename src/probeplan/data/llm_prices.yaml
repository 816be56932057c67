# Prices of language models, in US dollars per million tokens (input = prompt, output = completion),
# as published by OpenAI for its API (standard tier, no batch or cache discount). A run's cost is
# tokens_in * input / 1e6 + tokens_out * output / 1e6 per call, summed over its transcript.
#
# A model is found by its exact name, else by the longest name here that it starts with followed by
# "-" (gpt-4o-2024-08-06 is priced as gpt-4o, gpt-4o-mini-2024-07-18 as gpt-4o-mini). A model not
# listed (a local server's) has no price: its calls are counted, their cost is not, and the run says so.
#
# Override or extend this table with a YAML file of the same form named by $PROBEPLAN_PRICES:
#   models:
#     my-local-model: {input: 0, output: 0}
#     gpt-4o: {input: 2.5, output: 10}
currency: USD
per_tokens: 1000000
checked: "2026-12"
models:
  gpt-4o: {input: 2.50, output: 10.00}
  gpt-4o-2024-05-13: {input: 5.00, output: 15.00}
  gpt-4o-mini: {input: 0.15, output: 0.60}
  gpt-4.1: {input: 2.00, output: 8.00}
  gpt-4.1-mini: {input: 0.40, output: 1.60}
  gpt-4.1-nano: {input: 0.10, output: 0.40}
  gpt-4-turbo: {input: 10.00, output: 30.00}
  o4-mini: {input: 1.10, output: 4.40}
  o3: {input: 2.00, output: 8.00}
