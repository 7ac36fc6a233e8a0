// placeholder: being written for issue 5
